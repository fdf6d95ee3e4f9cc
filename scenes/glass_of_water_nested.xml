<!-- A square glass cup of water modelled as modellers model it: two closed, overlapping volumes.
     The glass is one closed surface (meshes/cup.obj); the water is a box that overlaps the cup's
     walls and floor by 0.03. snell's `priority` (a nested-dielectric extension; Mitsuba rejects it)
     says the glass (2) owns the overlap, so the water's surfaces inside the glass are no interface
     at all, and where the water meets the glass the interface is glass|water (1.5 | 1.333). It
     renders as glass_of_water_cup.xml, the same cup written as Mitsuba needs it (four explicit
     surfaces), and is checked against Mitsuba's render of that file
     (crates/scene/tests/mitsuba.rs).
     snell render scenes/glass_of_water_nested.xml -o glass_of_water_nested.png -->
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

    <!-- The glass: one closed surface, outside air (n = 1.0), inside glass (n = 1.5). -->
    <shape type="obj">
        <string name="filename" value="meshes/cup.obj"/>
        <boolean name="face_normals" value="true"/>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.5"/>
            <float name="ext_ior" value="1.0"/>
            <integer name="priority" value="2"/>
        </bsdf>
    </shape>

    <!-- The water: a box from y = 0.175 to the water level 1.1, 0.03 into the walls and floor. -->
    <shape type="cube">
        <transform name="to_world">
            <scale x="0.53" y="0.4625" z="0.53"/>
            <translate y="0.6375"/>
        </transform>
        <bsdf type="dielectric">
            <string name="int_ior" value="water"/>
            <float name="ext_ior" value="1.0"/>
            <integer name="priority" value="1"/>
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
