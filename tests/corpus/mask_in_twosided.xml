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
    <bsdf type="twosided" id="leaf">
        <bsdf type="mask">
            <float name="opacity" value="0.5"/>
            <bsdf type="diffuse"/>
        </bsdf>
    </bsdf>
    <shape type="rectangle"><ref id="leaf"/></shape>
</scene>
