<!-- The square glass cup of water of glass_of_water_nested.xml written as Mitsuba needs it: four
     explicit surfaces, each with the indices on its two sides (meshes made by scenes/make_meshes.py).
     The reference the agreement test compares glass_of_water_nested.xml with is Mitsuba's render of
     this file.
     snell render scenes/glass_of_water_cup.xml -o glass_of_water_cup.png -->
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

    <!-- Outside and rim: glass | air. -->
    <shape type="obj">
        <string name="filename" value="meshes/cup_outside.obj"/>
        <boolean name="face_normals" value="true"/>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.5"/>
            <float name="ext_ior" value="1.0"/>
        </bsdf>
    </shape>

    <!-- The cavity's walls above the water: glass | air (normals into the cavity, the air). -->
    <shape type="obj">
        <string name="filename" value="meshes/cup_inside_air.obj"/>
        <boolean name="face_normals" value="true"/>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.5"/>
            <float name="ext_ior" value="1.0"/>
        </bsdf>
    </shape>

    <!-- The walls below the water and the floor: glass | water (normals into the water). -->
    <shape type="obj">
        <string name="filename" value="meshes/cup_inside_water.obj"/>
        <boolean name="face_normals" value="true"/>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.5"/>
            <string name="ext_ior" value="water"/>
        </bsdf>
    </shape>

    <!-- The water's surface: water | air (normal up). -->
    <shape type="obj">
        <string name="filename" value="meshes/water_top.obj"/>
        <boolean name="face_normals" value="true"/>
        <bsdf type="dielectric">
            <string name="int_ior" value="water"/>
            <float name="ext_ior" value="1.0"/>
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
