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
    <bsdf type="twosided" id="paper">
        <bsdf type="diffuse">
            <texture type="checkerboard" name="reflectance"/>
        </bsdf>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.2"/>
        </bsdf>
    </bsdf>
    <shape type="cube"><ref id="paper"/></shape>
</scene>
