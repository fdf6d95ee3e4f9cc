<scene version="3.0.0">
    <path value="assets"/>
    <default name="spp" value="4"/>
    <integrator type="moment"><integrator type="path"><integer name="max_depth" value="3"/></integrator></integrator>
    <sensor type="perspective"><float name="focus_distance" value="6"/><float name="fov" value="30"/>
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler></sensor>
    <emitter type="area" id="glow"><spectrum name="radiance" value="400:1, 500:8, 600:2, 700:0.5"/></emitter>
    <spectrum type="srgb" id="tint"><rgb name="color" value="0.2, 0.4, 0.6"/></spectrum>
    <emitter type="constant"><spectrum name="radiance" filename="flat.spd"/></emitter>
    <shape type="serialized"><string name="filename" value="m.serialized"/><integer name="shape_index" value="1"/>
        <bsdf type="diffuse"><spectrum name="reflectance" value="400:0.1, 700:0.9"/></bsdf></shape>
    <shape type="serialized"><string name="filename" value="m.serialized"/><boolean name="face_normals" value="true"/>
        <bsdf type="diffuse"><ref name="reflectance" id="tint"/></bsdf></shape>
    <shape type="sphere"><ref id="glow"/><point name="center" x="0" y="3" z="0"/></shape>
    <shape type="sphere"><bsdf type="conductor"><spectrum name="eta" value="400:0.2, 700:0.3"/><spectrum name="k" value="3"/></bsdf></shape>
</scene>
