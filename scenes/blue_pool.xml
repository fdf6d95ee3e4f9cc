<!-- A pool of blue water: a box of water (n = 1.333) whose medium absorbs red most and scatters a
     little, over a tiled floor inside it; the floor is lit through the water's surface. Rendered
     with volpath; compared with Mitsuba 3's volpath (mitsuba.rs).
     snell render scenes/blue_pool.xml -o blue_pool.png -->
<scene version="3.0.0">
    <default name="spp" value="256"/>
    <default name="res" value="320"/>
    <default name="max_depth" value="32"/>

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

    <medium type="homogeneous" id="pool">
        <rgb name="sigma_t" value="0.9, 0.25, 0.12"/>
        <float name="scale" value="1.2"/>
        <rgb name="albedo" value="0.1, 0.3, 0.5"/>
        <phase type="hg">
            <float name="g" value="0.8"/>
        </phase>
    </medium>
    <!-- The water: 2.4 wide, 0.8 deep, its surface at y = 0.8. -->
    <shape type="cube">
        <transform name="to_world">
            <scale x="1.2" y="0.4" z="1.2"/>
            <translate y="0.4"/>
        </transform>
        <bsdf type="dielectric">
            <string name="int_ior" value="water"/>
            <float name="ext_ior" value="1.0"/>
        </bsdf>
        <ref name="interior" id="pool"/>
    </shape>
    <!-- Tiles inside the water, just above its floor. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="1.15"/>
            <rotate x="1" angle="-90"/>
            <translate y="0.02"/>
        </transform>
        <bsdf type="diffuse">
            <texture name="reflectance" type="checkerboard">
                <rgb name="color0" value="0.9, 0.9, 0.85"/>
                <rgb name="color1" value="0.2, 0.5, 0.7"/>
                <transform name="to_uv"><scale x="6" y="6"/></transform>
            </texture>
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
