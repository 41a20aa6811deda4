<?xml version="1.0" encoding="utf-8"?>
<!-- Cornell box with spheres: the camera, walls and light of cbox.xml, with the two boxes
     replaced by a mirror ball (left, back) and a glass ball (right, front) resting on the
     floor. The light reaches the floor under the glass ball only through specular
     refraction, a caustic that light sampling cannot find and BSDF sampling finds only
     by chance: the classic hard case for a path tracer. Linear RGB. -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="8"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="39.3077"/>
        <string name="fov_axis" value="smaller"/>
        <float name="near_clip" value="0.001"/>
        <float name="far_clip" value="100"/>
        <transform name="to_world">
            <lookat origin="0, 0, 3.9" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="64"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="256"/>
            <integer name="height" value="256"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <bsdf type="diffuse" id="white">
        <rgb name="reflectance" value="0.885809, 0.698859, 0.666422"/>
    </bsdf>
    <bsdf type="diffuse" id="red">
        <rgb name="reflectance" value="0.570068, 0.0430135, 0.0443706"/>
    </bsdf>
    <bsdf type="diffuse" id="green">
        <rgb name="reflectance" value="0.105421, 0.37798, 0.076425"/>
    </bsdf>

    <shape type="rectangle" id="light">
        <transform name="to_world">
            <scale x="0.23" y="0.19" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0" y="0.99" z="0.01"/>
        </transform>
        <ref id="white"/>
        <emitter type="area">
            <rgb name="radiance" value="18.387, 13.9873, 6.75357"/>
        </emitter>
    </shape>
    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <translate x="0" y="-1" z="0"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle" id="ceiling">
        <transform name="to_world">
            <rotate x="1" angle="90"/>
            <translate x="0" y="1" z="0"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle" id="back">
        <transform name="to_world">
            <translate x="0" y="0" z="-1"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle" id="green-wall">
        <transform name="to_world">
            <rotate y="1" angle="-90"/>
            <translate x="1" y="0" z="0"/>
        </transform>
        <ref id="green"/>
    </shape>
    <shape type="rectangle" id="red-wall">
        <transform name="to_world">
            <rotate y="1" angle="90"/>
            <translate x="-1" y="0" z="0"/>
        </transform>
        <ref id="red"/>
    </shape>
    <bsdf type="conductor" id="mirror">
        <string name="material" value="none"/>
        <rgb name="specular_reflectance" value="0.95, 0.95, 0.95"/>
    </bsdf>
    <bsdf type="dielectric" id="glass">
        <float name="int_ior" value="1.5"/>
        <float name="ext_ior" value="1.0"/>
    </bsdf>
    <!-- mirror ball, left and towards the back, resting on the floor (y = -1 + radius) -->
    <shape type="sphere" id="mirror-ball">
        <point name="center" value="-0.42, -0.67, -0.38"/>
        <float name="radius" value="0.33"/>
        <ref id="mirror"/>
    </shape>
    <!-- glass ball, right and towards the front; it focuses the ceiling light into a
         caustic on the floor beneath it -->
    <shape type="sphere" id="glass-ball">
        <point name="center" value="0.42, -0.67, 0.32"/>
        <float name="radius" value="0.33"/>
        <ref id="glass"/>
    </shape>
</scene>
