<?xml version="1.0" encoding="utf-8"?>
<scene version="3.0.0">
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <film type="hdrfilm">
            <integer name="width" value="32"/>
            <integer name="height" value="24"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <emitter type="spot">
        <rgb name="texture" value="0.2, 0.4, 0.8"/>
    </emitter>
    <shape type="cube"/>
</scene>
