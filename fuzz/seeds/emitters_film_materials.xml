<scene version="3.0.0">
  <integrator type="ptracer"><integer name="max_depth" value="4"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="45"/>
    <transform name="to_world"><lookat origin="0, 2, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm">
      <integer name="width" value="8"/><integer name="height" value="6"/>
      <integer name="crop_offset_x" value="2"/><integer name="crop_width" value="4"/>
      <rfilter type="lanczos"><integer name="lobes" value="2"/></rfilter>
    </film>
  </sensor>
  <emitter type="spot">
    <rgb name="intensity" value="15"/>
    <float name="cutoff_angle" value="30"/>
    <float name="beam_width" value="15"/>
    <texture name="texture" type="checkerboard"/>
    <transform name="to_world"><lookat origin="0, 3, 0" target="0, 0, 0" up="0, 0, 1"/></transform>
  </emitter>
  <emitter type="projector">
    <float name="scale" value="5"/>
    <texture name="irradiance" type="checkerboard"/>
    <transform name="to_world"><lookat origin="1, 3, 0" target="1, 0, 0" up="0, 0, 1"/></transform>
  </emitter>
  <shape type="rectangle">
    <transform name="to_world"><rotate x="1" angle="-90"/><scale value="4"/></transform>
    <bsdf type="principled">
      <rgb name="base_color" value="0.2, 0.8, 0.1"/>
      <float name="metallic" value="0.5"/>
      <float name="clearcoat" value="1"/>
    </bsdf>
  </shape>
  <shape type="sphere">
    <bsdf type="roughconductor"><texture name="specular_reflectance" type="checkerboard"/></bsdf>
    <emitter type="area"><texture name="radiance" type="checkerboard"/></emitter>
  </shape>
</scene>
