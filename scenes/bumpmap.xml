<!-- Bump mapping (Mitsuba's bumpmap) in the box of mirror_metal.xml: one height field
     (textures/bumps.png, made by make_bumps.py) on a diffuse floor (a rectangle, the field tiled),
     a diffuse back wall (a mesh whose UVs are turned: ∂p/∂u, ∂p/∂v from the UVs), a rough gold
     sphere and a diffuse sphere (the sphere's parameterisation), with different scales.
     snell render scenes/bumpmap.xml -o bumpmap.png -->
<scene version="3.0.0">
    <default name="spp" value="256"/>
    <default name="res" value="320"/>

    <integrator type="path">
        <integer name="max_depth" value="8"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 1, 3.9" target="0, 0.9, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <texture type="bitmap" id="bumps">
        <string name="filename" value="textures/bumps.png"/>
        <boolean name="raw" value="true"/>
    </texture>

    <bsdf type="diffuse" id="white"><rgb name="reflectance" value="0.73"/></bsdf>
    <bsdf type="diffuse" id="red"><rgb name="reflectance" value="0.63, 0.065, 0.05"/></bsdf>
    <bsdf type="diffuse" id="green"><rgb name="reflectance" value="0.14, 0.45, 0.091"/></bsdf>

    <!-- The room [-1, 1] × [0, 2] × [-1, 1], every wall facing in. -->
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="-90"/></transform>
        <bsdf type="bumpmap">
            <texture type="bitmap">
                <string name="filename" value="textures/bumps.png"/>
                <boolean name="raw" value="true"/>
                <transform name="to_uv"><scale x="2" y="3"/></transform>
            </texture>
            <float name="scale" value="0.15"/>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.73"/></bsdf>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="90"/><translate y="2"/></transform>
        <ref id="white"/>
    </shape>
    <shape type="obj">
        <string name="filename" value="meshes/bump_wall.obj"/>
        <bsdf type="bumpmap">
            <ref id="bumps"/>
            <float name="scale" value="0.1"/>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.6, 0.6, 0.7"/></bsdf>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate y="1" angle="90"/><translate x="-1" y="1"/></transform>
        <ref id="red"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate y="1" angle="-90"/><translate x="1" y="1"/></transform>
        <ref id="green"/>
    </shape>

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.35"/>
            <rotate x="1" angle="90"/>
            <translate y="1.99"/>
        </transform>
        <emitter type="area"><rgb name="radiance" value="17, 12, 4"/></emitter>
    </shape>

    <shape type="sphere">
        <point name="center" x="-0.45" y="0.4" z="-0.3"/>
        <float name="radius" value="0.4"/>
        <bsdf type="bumpmap">
            <ref id="bumps"/>
            <float name="scale" value="0.4"/>
            <bsdf type="roughconductor">
                <string name="material" value="Au"/>
                <string name="distribution" value="ggx"/>
                <float name="alpha" value="0.15"/>
            </bsdf>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.5" y="0.33" z="0.2"/>
        <float name="radius" value="0.33"/>
        <bsdf type="bumpmap">
            <ref id="bumps"/>
            <float name="scale" value="0.25"/>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.35, 0.7"/></bsdf>
        </bsdf>
    </shape>
</scene>
