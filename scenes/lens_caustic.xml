<!-- A biconvex glass lens (an OBJ mesh with smooth normals; surface radius 2.2, f ≈ 2.2) focuses a
     distant spherical light into a bright caustic on the floor. A unidirectional path tracer needs
     many samples for this: the light is small as seen from the floor.
     snell render scenes/lens_caustic.xml -o lens_caustic.png -->
<scene version="3.0.0">
    <default name="spp" value="1024"/>
    <default name="res" value="320"/>
    <default name="light_radius" value="1.0"/>
    <default name="light_radiance" value="120"/>

    <integrator type="path">
        <integer name="max_depth" value="12"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world">
            <lookat origin="0, 6.0, 4.2" target="0, 0.9, 0" up="0, 1, 0"/>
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

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="6"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.75"/>
        </bsdf>
    </shape>

    <!-- The lens axis is the mesh's z; turn it to y and hold it 2.6 above the floor. -->
    <shape type="obj">
        <string name="filename" value="meshes/lens.obj"/>
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <translate y="2.6"/>
        </transform>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.5"/>
            <float name="ext_ior" value="1.0"/>
        </bsdf>
    </shape>

    <shape type="sphere">
        <point name="center" x="0" y="13" z="0"/>
        <float name="radius" value="$light_radius"/>
        <emitter type="area">
            <rgb name="radiance" value="$light_radiance"/>
        </emitter>
    </shape>

    <emitter type="constant">
        <rgb name="radiance" value="0.08"/>
    </emitter>
</scene>
