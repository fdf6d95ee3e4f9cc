<!-- A rough glass of water: glass_of_water.xml with both interfaces rough (GGX, alpha = 0.08):
     the air-glass boundary (int_ior 1.5, ext_ior 1.0) and the water-glass one (int_ior "water",
     ext_ior 1.5), each a roughdielectric.
     snell render scenes/rough_glass_of_water.xml -o rough_glass_of_water.png -->
<scene version="3.0.0">
    <default name="spp" value="256"/>
    <default name="res" value="320"/>
    <default name="max_depth" value="24"/>

    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="1.6, 2.0, 4.6" target="0, 0.8, 0" up="0, 1, 0"/>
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
            <rgb name="color0" value="0.85, 0.8, 0.7"/>
            <rgb name="color1" value="0.15, 0.25, 0.5"/>
            <transform name="to_uv">
                <scale x="10" y="10"/>
            </transform>
        </texture>
    </bsdf>

    <!-- Floor and back wall. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="5"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <ref id="checks"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="5"/>
            <translate x="0" y="5" z="-2"/>
        </transform>
        <ref id="checks"/>
    </shape>

    <!-- The glass: outside air (n = 1.0), inside glass (n = 1.5); 1.8 tall. -->
    <shape type="cube">
        <transform name="to_world">
            <scale x="0.6" y="0.9" z="0.6"/>
            <translate y="0.905"/>
        </transform>
        <bsdf type="roughdielectric">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.08"/>
            <float name="int_ior" value="1.5"/>
            <float name="ext_ior" value="1.0"/>
        </bsdf>
    </shape>

    <!-- The water inside it: inside water (Mitsuba's named 'water', 1.333), outside the glass. -->
    <shape type="cube">
        <transform name="to_world">
            <scale x="0.5" y="0.65" z="0.5"/>
            <translate y="0.8"/>
        </transform>
        <bsdf type="roughdielectric">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.08"/>
            <string name="int_ior" value="water"/>
            <float name="ext_ior" value="1.5"/>
        </bsdf>
    </shape>

    <shape type="sphere">
        <point name="center" x="-1.5" y="6" z="3"/>
        <float name="radius" value="1"/>
        <emitter type="area">
            <rgb name="radiance" value="6, 6, 5.5"/>
        </emitter>
    </shape>

    <emitter type="constant">
        <rgb name="radiance" value="0.35"/>
    </emitter>
</scene>
