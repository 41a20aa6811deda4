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
    <bsdf type="roughdielectric" id="m">
        <string name="distribution" value="ggx"/>
        <float name="alpha" value="-0.1"/>
    </bsdf>
    <shape type="cube"><ref id="m"/></shape>
</scene>
