<!-- Thin principled sheets (principledthin) in front of a checkered wall lit from above and from
     behind: a leaf-like sheet that passes diffuse light (left), a frosted thin pane with a tinted
     reflection (middle), and a sheet whose base colour, spec_trans, diff_trans and eta are
     textures (right).
     snell render scenes/principled_thin.xml -o principled_thin.png -->
<scene version="3.0.0">
    <default name="spp" value="256"/>
    <default name="res" value="320"/>

    <integrator type="path">
        <integer name="max_depth" value="10"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="42"/>
        <transform name="to_world">
            <lookat origin="0, 0.75, 3.2" target="0, 0.55, 0" up="0, 1, 0"/>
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

    <!-- The floor and a checkered back wall. -->
    <shape type="rectangle">
        <transform name="to_world"><scale value="2"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.6, 0.6, 0.55"/></bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="2"/><translate y="1" z="-1.2"/></transform>
        <bsdf type="diffuse">
            <texture name="reflectance" type="checkerboard">
                <rgb name="color0" value="0.75, 0.75, 0.7"/>
                <rgb name="color1" value="0.08, 0.1, 0.25"/>
                <transform name="to_uv"><scale value="6"/></transform>
            </texture>
        </bsdf>
    </shape>

    <!-- A light above, and a warm strip behind the sheets. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.6" y="0.4"/>
            <rotate x="1" angle="90"/>
            <translate y="2.2" z="0.8"/>
        </transform>
        <emitter type="area"><rgb name="radiance" value="9, 8, 7"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1.4" y="0.12"/>
            <translate y="0.75" z="-1.0"/>
        </transform>
        <emitter type="area"><rgb name="radiance" value="6, 3.5, 1.5"/></emitter>
    </shape>

    <!-- Left: a leaf, half its diffuse light passed through, with sheen. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.3" y="0.45"/>
            <rotate y="1" angle="25"/>
            <translate x="-0.72" y="0.5" z="-0.1"/>
        </transform>
        <bsdf type="principledthin">
            <rgb name="base_color" value="0.25, 0.6, 0.12"/>
            <float name="roughness" value="0.6"/>
            <float name="diff_trans" value="1.0"/>
            <float name="sheen" value="0.5"/>
            <float name="sheen_tint" value="0.6"/>
            <float name="flatness" value="0.3"/>
        </bsdf>
    </shape>
    <!-- Middle: a frosted thin pane, tinted reflection, slightly anisotropic. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.3" y="0.45"/>
            <rotate y="1" angle="-10"/>
            <translate x="0" y="0.5" z="0.1"/>
        </transform>
        <bsdf type="principledthin">
            <rgb name="base_color" value="0.9, 0.85, 0.95"/>
            <float name="roughness" value="0.25"/>
            <float name="anisotropic" value="0.4"/>
            <float name="spec_trans" value="0.9"/>
            <float name="eta" value="1.5"/>
            <float name="spec_tint" value="0.5"/>
            <float name="diff_trans" value="0.5"/>
        </bsdf>
    </shape>
    <!-- Right: spec_trans, diff_trans and eta as bitmaps of 3 × 3 squares
         (scenes/make_thin_textures.py), under a checkered base colour. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.3" y="0.45"/>
            <rotate y="1" angle="-30"/>
            <translate x="0.72" y="0.5" z="-0.1"/>
        </transform>
        <bsdf type="principledthin">
            <texture name="base_color" type="checkerboard">
                <rgb name="color0" value="0.8, 0.3, 0.25"/>
                <rgb name="color1" value="0.85, 0.75, 0.3"/>
                <transform name="to_uv"><scale value="2"/></transform>
            </texture>
            <float name="roughness" value="0.4"/>
            <texture name="spec_trans" type="bitmap">
                <string name="filename" value="textures/thin_spec_trans.exr"/>
            </texture>
            <texture name="diff_trans" type="bitmap">
                <string name="filename" value="textures/thin_diff_trans.exr"/>
            </texture>
            <texture name="eta" type="bitmap">
                <string name="filename" value="textures/thin_eta.exr"/>
            </texture>
        </bsdf>
    </shape>
</scene>
