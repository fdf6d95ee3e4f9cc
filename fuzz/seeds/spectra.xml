<scene version="3.0.0">
    <sensor type="thinlens"><float name="aperture_radius" value="0.05"/><float name="far_clip" value="20"/></sensor>
    <emitter type="point"><spectrum name="intensity" value="5"/><point name="position" x="0" y="4" z="0"/></emitter>
    <emitter type="directional"><spectrum name="irradiance" type="d65"><float name="scale" value="2"/></spectrum></emitter>
    <shape type="rectangle"><bsdf type="dielectric"><spectrum name="specular_reflectance" value="380:0.5, 780:1"/></bsdf></shape>
    <shape type="cube"><bsdf type="diffuse"><texture type="checkerboard" name="reflectance"><spectrum name="color0" value="400:0.2, 700:0.8"/></texture></bsdf></shape>
</scene>
