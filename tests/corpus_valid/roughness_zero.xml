<?xml version="1.0" encoding="utf-8"?>
<!-- valid but degenerate: near-perfectly smooth GGX (alpha 1e-4) and nearly index-matched glass (IOR 1.0001) under a small area light -->
<scene version="3.0.0">
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 0, 3.9" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="4"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="24"/>
            <integer name="height" value="16"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <bsdf type="diffuse" id="white">
        <rgb name="reflectance" value="0.8"/>
    </bsdf>
    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <translate y="-1"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle" id="back">
        <transform name="to_world">
            <translate z="-1"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="cube" id="box">
        <transform name="to_world">
            <scale value="0.3"/>
            <rotate y="1" angle="20"/>
            <translate x="0.3" y="-0.7"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.6"/>
            <rotate x="1" angle="-60"/>
            <translate x="-0.3" y="-0.5"/>
        </transform>
        <bsdf type="roughconductor">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.0001"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="0.4, 0.1, 0.2"/>
        <float name="radius" value="0.25"/>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.0001"/>
        </bsdf>
    </shape>
    <shape type="disk">
        <transform name="to_world">
            <scale value="0.1"/>
            <rotate x="1" angle="90"/>
            <translate y="0.9"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="50"/>
        </emitter>
    </shape>
</scene>
