<?xml version="1.0"?>
<scene version="3.0.0">
    <integrator type="path">
        <boolean name="hide_emitters" value="yes"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <film type="hdrfilm">
            <integer name="width" value="32"/>
            <integer name="height" value="24"/>
            <rfilter type="box"/>
        </film>
    </sensor>
</scene>
