<?xml version="1.0" encoding="utf-8"?>
<!-- valid but degenerate: a tiny, very intense sphere light (radius 1e-4, radiance 1e9) and a point light of intensity 1e6 -->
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
    <shape type="sphere">
        <point name="center" value="0, 0.5, 0"/>
        <float name="radius" value="0.0001"/>
        <emitter type="area">
            <rgb name="radiance" value="1e9"/>
        </emitter>
    </shape>
    <emitter type="point">
        <point name="position" value="-0.5, 0.5, 0.5"/>
        <rgb name="intensity" value="1e6"/>
    </emitter>
</scene>
