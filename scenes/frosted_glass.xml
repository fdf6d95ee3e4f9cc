<!-- Frosted glass: the glass sphere of glass_sphere.xml (n = 1.5) with an etched surface, a
     Beckmann rough dielectric with alpha = 0.15 (Walter et al. 2007): every microfacet refracts and
     reflects by the smooth-boundary laws, so the checks behind it blur and the caustic spreads.
     snell render scenes/frosted_glass.xml -o frosted_glass.png -->
<scene version="3.0.0">
    <default name="spp" value="256"/>
    <default name="res" value="320"/>
    <default name="max_depth" value="16"/>

    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="38"/>
        <transform name="to_world">
            <lookat origin="0, 2.4, 5.2" target="0, 0.7, 0" up="0, 1, 0"/>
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

    <bsdf type="diffuse" id="checks">
        <texture name="reflectance" type="checkerboard">
            <rgb name="color0" value="0.8, 0.8, 0.78"/>
            <rgb name="color1" value="0.1, 0.12, 0.2"/>
            <transform name="to_uv">
                <scale x="8" y="8"/>
            </transform>
        </texture>
    </bsdf>

    <!-- The floor: an 8 × 8 square at y = 0, facing up. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="4"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <ref id="checks"/>
    </shape>

    <shape type="sphere">
        <point name="center" x="0" y="0.8" z="0"/>
        <float name="radius" value="0.8"/>
        <bsdf type="roughdielectric">
            <string name="distribution" value="beckmann"/>
            <float name="alpha" value="0.15"/>
            <float name="int_ior" value="1.5"/>
            <float name="ext_ior" value="1.0"/>
        </bsdf>
    </shape>

    <!-- A large square light overhead, facing down. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="1.2"/>
            <rotate x="1" angle="90"/>
            <translate x="1" y="5" z="1"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="12, 11.5, 10.5"/>
        </emitter>
    </shape>

    <emitter type="constant">
        <rgb name="radiance" value="0.25, 0.3, 0.4"/>
    </emitter>
</scene>
