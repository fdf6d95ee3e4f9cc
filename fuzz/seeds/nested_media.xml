<scene version="3.0.0">
    <integrator type="volpath"><integer name="max_depth" value="8"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world"><lookat origin="0,0,4" target="0,0,0" up="0,1,0"/></transform>
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
        <ref id="fog"/>
    </sensor>
    <medium type="homogeneous" id="fog">
        <rgb name="sigma_t" value="0.1, 0.2, 0.3"/><float name="scale" value="0.5"/>
        <float name="albedo" value="0.9"/>
        <phase type="hg"><float name="g" value="0.4"/></phase>
    </medium>
    <shape type="sphere">
        <bsdf type="dielectric"><float name="int_ior" value="1.5"/><float name="ext_ior" value="1"/>
            <integer name="priority" value="2"/></bsdf>
        <medium type="homogeneous" name="interior"><float name="albedo" value="0"/></medium>
    </shape>
    <shape type="cube">
        <bsdf type="roughdielectric"><float name="alpha" value="0.1"/><float name="ext_ior" value="1"/>
            <integer name="priority" value="1"/></bsdf>
        <ref name="exterior" id="fog"/>
    </shape>
    <shape type="rectangle">
        <bsdf type="bumpmap"><texture type="checkerboard"/><bsdf type="principledthin"/></bsdf>
    </shape>
    <shape type="disk">
        <bsdf type="normalmap"><rgb name="normalmap" value="0.6, 0.5, 0.9"/>
            <boolean name="flip_invalid_normals" value="false"/><bsdf type="diffuse"/></bsdf>
    </shape>
    <emitter type="constant"/>
</scene>
