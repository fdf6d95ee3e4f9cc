<!-- A zoomed-in view of a small environment map (32 × 16, Radiance .hdr): each texel covers about 12
     pixels, so the bilinear lookup, Mitsuba's texel mapping in φ and θ and the seam at u = 0 (the
     view straddles it) are visible. The map is made by scripts/reference/render_envmap_zoom.py.
     snell render scenes/envmap_zoom.xml -o envmap_zoom.png -->
<scene version="3.0.0">
    <default name="spp" value="256"/>
    <default name="res" value="96"/>

    <integrator type="path"/>

    <sensor type="perspective">
        <float name="fov" value="90"/>
        <transform name="to_world">
            <lookat origin="0, 0, 0" target="0.15, 0.35, -1" up="0, 1, 0"/>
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

    <emitter type="envmap">
        <string name="filename" value="textures/envmap_zoom.hdr"/>
        <float name="scale" value="1.5"/>
        <transform name="to_world">
            <rotate y="1" angle="20"/>
        </transform>
    </emitter>
</scene>
