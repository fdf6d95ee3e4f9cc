<!-- Principled materials in the box of mirror_metal.xml: a sheen-and-tint dielectric (back left),
     an anisotropic gold-coloured metal (back right), a rough transmitting glass (front left) and a
     clear-coated cube whose metallic weight and roughness are checkerboard textures (front right).
     snell render scenes/principled.xml -o principled.png -->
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
        <point name="center" x="-0.5" y="0.3" z="-0.45"/>
        <float name="radius" value="0.3"/>
        <bsdf type="principled">
            <rgb name="base_color" value="0.15, 0.45, 0.2"/>
            <float name="roughness" value="0.4"/>
            <float name="sheen" value="0.8"/>
            <float name="sheen_tint" value="0.5"/>
            <float name="spec_tint" value="0.5"/>
            <float name="flatness" value="0.3"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.45" y="0.35" z="-0.4"/>
        <float name="radius" value="0.35"/>
        <bsdf type="principled">
            <rgb name="base_color" value="0.9, 0.6, 0.25"/>
            <float name="metallic" value="1"/>
            <float name="roughness" value="0.35"/>
            <float name="anisotropic" value="0.7"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="-0.35" y="0.28" z="0.45"/>
        <float name="radius" value="0.28"/>
        <bsdf type="principled">
            <rgb name="base_color" value="0.95, 0.9, 0.8"/>
            <float name="spec_trans" value="1"/>
            <float name="roughness" value="0.3"/>
            <float name="eta" value="1.5"/>
        </bsdf>
    </shape>
    <shape type="cube">
        <transform name="to_world">
            <scale value="0.22"/>
            <rotate y="1" angle="30"/>
            <translate x="0.4" y="0.221" z="0.4"/>
        </transform>
        <bsdf type="principled">
            <rgb name="base_color" value="0.7, 0.1, 0.1"/>
            <texture name="metallic" type="checkerboard">
                <float name="color0" value="0.8"/>
                <float name="color1" value="0.1"/>
                <transform name="to_uv"><scale value="4"/></transform>
            </texture>
            <texture name="roughness" type="checkerboard">
                <float name="color0" value="0.3"/>
                <float name="color1" value="0.6"/>
                <transform name="to_uv"><scale value="4"/></transform>
            </texture>
            <float name="clearcoat" value="1"/>
            <float name="clearcoat_gloss" value="0.7"/>
            <float name="specular" value="0.6"/>
        </bsdf>
    </shape>
</scene>
