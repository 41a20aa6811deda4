<?xml version="1.0" encoding="utf-8"?>
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm">
            <rfilter type="blackman"/>
        </film>
    </sensor>
</scene>
