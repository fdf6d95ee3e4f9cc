<!-- Rough metals in the box of mirror_metal.xml: a gold sphere (named 'Au', GGX, alpha = 0.2), a
     brushed copper sphere (Beckmann, anisotropic: alpha_u = 0.05 along the sphere's u, alpha_v = 0.3)
     and a copper cube (Beckmann, alpha = 0.1): the conductor Fresnel on every microfacet.
     snell render scenes/rough_metals.xml -o rough_metals.png -->
<scene version="3.0.0">
    <default name="spp" value="256"/>
    <default name="res" value="320"/>

    <integrator type="path">
        <integer name="max_depth" value="12"/>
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

    <bsdf type="diffuse" id="white"><rgb name="reflectance" value="0.73"/></bsdf>
    <bsdf type="diffuse" id="red"><rgb name="reflectance" value="0.63, 0.065, 0.05"/></bsdf>
    <bsdf type="diffuse" id="green"><rgb name="reflectance" value="0.14, 0.45, 0.091"/></bsdf>

    <!-- The room [-1, 1] × [0, 2] × [-1, 1], every wall facing in. -->
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="-90"/></transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="90"/><translate y="2"/></transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><translate y="1" z="-1"/></transform>
        <ref id="white"/>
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
        <point name="center" x="-0.45" y="0.35" z="-0.2"/>
        <float name="radius" value="0.35"/>
        <bsdf type="roughconductor">
            <string name="material" value="Au"/>
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.2"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.5" y="0.3" z="0.2"/>
        <float name="radius" value="0.3"/>
        <bsdf type="roughconductor">
            <string name="material" value="Cu"/>
            <float name="alpha_u" value="0.05"/>
            <float name="alpha_v" value="0.3"/>
        </bsdf>
    </shape>
    <shape type="cube">
        <transform name="to_world">
            <scale value="0.2"/>
            <rotate y="1" angle="30"/>
            <translate x="0.35" y="0.201" z="-0.6"/>
        </transform>
        <bsdf type="roughconductor">
            <string name="material" value="Cu"/>
            <float name="alpha" value="0.1"/>
        </bsdf>
    </shape>
</scene>
