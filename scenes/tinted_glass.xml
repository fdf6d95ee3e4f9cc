<!-- Coloured glass: a sphere and a cube of glass (n = 1.5) that absorb (a homogeneous medium of
     albedo 0 inside each, Beer-Lambert's exp(-sigma_t d) in closed form), thicker paths through them
     deeper in colour. Rendered with volpath; compared with Mitsuba 3's volpath (mitsuba.rs).
     snell render scenes/tinted_glass.xml -o tinted_glass.png -->
<scene version="3.0.0">
    <default name="spp" value="256"/>
    <default name="res" value="320"/>
    <default name="max_depth" value="24"/>

    <integrator type="volpath">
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

    <medium type="homogeneous" id="amber">
        <rgb name="sigma_t" value="0.1, 0.45, 0.9"/>
        <float name="scale" value="2"/>
        <float name="albedo" value="0"/>
    </medium>
    <medium type="homogeneous" id="teal">
        <rgb name="sigma_t" value="0.9, 0.2, 0.35"/>
        <float name="scale" value="1.5"/>
        <float name="albedo" value="0"/>
    </medium>
    <shape type="sphere">
        <point name="center" x="-0.55" y="0.6" z="0.2"/>
        <float name="radius" value="0.6"/>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.5"/>
            <float name="ext_ior" value="1.0"/>
        </bsdf>
        <ref name="interior" id="amber"/>
    </shape>
    <shape type="cube">
        <transform name="to_world">
            <scale x="0.4" y="0.5" z="0.4"/>
            <rotate y="1" angle="30"/>
            <translate x="0.75" y="0.505" z="-0.2"/>
        </transform>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.5"/>
            <float name="ext_ior" value="1.0"/>
        </bsdf>
        <ref name="interior" id="teal"/>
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
