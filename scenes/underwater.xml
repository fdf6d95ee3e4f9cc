<!-- The camera is under water (n = 1.333) looking up at the flat surface. Straight up, Snell's window:
     the whole sky squeezed into a cone of half-angle 48.6°, brighter by n² = 1.78 because radiance
     scales by (η1/η2)² across the surface. Outside the window the surface is a perfect mirror (total
     internal reflection) showing the pool's floor.
     snell render scenes/underwater.xml -o underwater.png -->
<scene version="3.0.0">
    <default name="spp" value="256"/>
    <default name="res" value="320"/>

    <integrator type="path">
        <integer name="max_depth" value="16"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="90"/>
        <transform name="to_world">
            <lookat origin="0, 0.8, 2.5" target="0, 2.6, -0.8" up="0, 1, 0"/>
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

    <!-- The water: a large box whose top face (y = 3) is the surface; the camera is inside. -->
    <shape type="cube">
        <transform name="to_world">
            <scale x="40" y="1.75" z="40"/>
            <translate y="1.25"/>
        </transform>
        <bsdf type="dielectric">
            <string name="int_ior" value="water"/>
            <string name="ext_ior" value="air"/>
        </bsdf>
    </shape>

    <!-- The pool floor, under water. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="39"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <texture name="reflectance" type="checkerboard">
                <rgb name="color0" value="0.7, 0.8, 0.75"/>
                <rgb name="color1" value="0.05, 0.25, 0.35"/>
                <transform name="to_uv">
                    <scale x="60" y="60"/>
                </transform>
            </texture>
        </bsdf>
    </shape>

    <!-- A warm square light high above the water, seen through the window. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="1.5"/>
            <rotate x="1" angle="90"/>
            <translate x="0" y="9" z="-2"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="8, 7, 5"/>
        </emitter>
    </shape>

    <emitter type="constant">
        <rgb name="radiance" value="0.2, 0.3, 0.5"/>
    </emitter>
</scene>
