<!-- Cylinders and instancing in the box of plastics.xml: a cylinder tube lamp (an area emitter along
     the z axis under the ceiling), and a shape group (a capped can: a cylinder and a disk; an open
     tube, two-sided, so its inside shows; a small flipped cylinder) placed three times by instances
     under rotations and scales.
     snell render scenes/cylinders.xml -o cylinders.png -->
<scene version="3.0.0">
    <default name="spp" value="256"/>
    <default name="res" value="320"/>

    <integrator type="path">
        <integer name="max_depth" value="8"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 1, 3.9" target="0, 0.9, 0" up="0, 1, 0"/>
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

    <bsdf type="diffuse" id="white"><rgb name="reflectance" value="0.73"/></bsdf>
    <bsdf type="diffuse" id="red"><rgb name="reflectance" value="0.63, 0.065, 0.05"/></bsdf>
    <bsdf type="diffuse" id="green"><rgb name="reflectance" value="0.14, 0.45, 0.091"/></bsdf>

    <!-- The room [-1, 1] × [0, 2] × [-1, 1], every wall facing in. -->
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="-90"/></transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="90"/><translate y="2"/></transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><translate y="1" z="-1"/></transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate y="1" angle="90"/><translate x="-1" y="1"/></transform>
        <ref id="red"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate y="1" angle="-90"/><translate x="1" y="1"/></transform>
        <ref id="green"/>
    </shape>

    <!-- The lamp: a tube of radius 0.05 from z = -0.8 to z = 0.4 under the ceiling. -->
    <shape type="cylinder">
        <point name="p0" x="0" y="1.85" z="-0.8"/>
        <point name="p1" x="0" y="1.85" z="0.4"/>
        <float name="radius" value="0.05"/>
        <emitter type="area"><rgb name="radiance" value="16, 13, 9"/></emitter>
    </shape>

    <shape type="shapegroup" id="set">
        <!-- A can: the wall and its lid. -->
        <shape type="cylinder">
            <point name="p1" x="0" y="0.5" z="0"/>
            <float name="radius" value="0.15"/>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.35, 0.7"/></bsdf>
        </shape>
        <shape type="disk">
            <transform name="to_world">
                <scale value="0.15"/><rotate x="1" angle="-90"/><translate y="0.5"/>
            </transform>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.7, 0.2"/></bsdf>
        </shape>
        <!-- An open tube lying on the floor, both sides diffuse. -->
        <shape type="cylinder">
            <point name="p0" x="0.3" y="0.12" z="-0.25"/>
            <point name="p1" x="0.3" y="0.12" z="0.25"/>
            <float name="radius" value="0.12"/>
            <bsdf type="twosided">
                <bsdf type="diffuse"><rgb name="reflectance" value="0.75, 0.3, 0.2"/></bsdf>
            </bsdf>
        </shape>
        <!-- A thin flipped cylinder: seen from outside only its inside faces the viewer. -->
        <shape type="cylinder">
            <point name="p0" x="-0.25" y="0" z="0.1"/>
            <point name="p1" x="-0.25" y="0.3" z="0.1"/>
            <float name="radius" value="0.06"/>
            <boolean name="flip_normals" value="true"/>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.6, 0.6, 0.6"/></bsdf>
        </shape>
    </shape>

    <shape type="instance">
        <ref id="set"/>
        <transform name="to_world"><translate x="-0.45" z="-0.35"/></transform>
    </shape>
    <shape type="instance">
        <ref id="set"/>
        <transform name="to_world">
            <rotate y="1" angle="60"/><scale value="0.8"/><translate x="0.45" z="-0.4"/>
        </transform>
    </shape>
    <shape type="instance">
        <ref id="set"/>
        <transform name="to_world">
            <rotate y="1" angle="-35"/><scale value="1.2"/><translate x="0.1" z="0.45"/>
        </transform>
    </shape>
</scene>
