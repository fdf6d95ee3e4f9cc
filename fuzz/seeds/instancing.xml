<scene version="3.0.0">
    <sensor type="perspective"><float name="fov" value="30"/>
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film></sensor>
    <shape type="cylinder"><point name="p0" x="0" y="2" z="0"/><point name="p1" x="1" y="2" z="0"/>
        <float name="radius" value="0.1"/><emitter type="area"><rgb name="radiance" value="5"/></emitter></shape>
    <shape type="shapegroup" id="g">
        <shape type="cylinder"><boolean name="flip_normals" value="true"/></shape>
        <shape type="sphere"><bsdf type="diffuse"/></shape>
    </shape>
    <shape type="instance"><ref id="g"/></shape>
    <shape type="instance"><ref id="g"/><transform name="to_world"><scale value="2"/><translate z="3"/></transform></shape>
    <shape type="instance"><shape type="shapegroup"><shape type="cube"/></shape></shape>
</scene>
