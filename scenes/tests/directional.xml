<?xml version="1.0" encoding="utf-8"?>
<!-- A directional light (the sun at infinity) casting the shadows of a ball and a box on a
     floor, given by a direction; a second, dim and bluish one given by a to_world. -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="4"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world">
            <lookat origin="0, 5, 4.5" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="64"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="64"/>
            <integer name="height" value="64"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="3"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.6, 0.6, 0.55"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="-0.6, 0.6, 0.3"/>
        <float name="radius" value="0.6"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.7, 0.3, 0.2"/>
        </bsdf>
    </shape>
    <shape type="cube">
        <transform name="to_world">
            <scale value="0.4"/>
            <rotate y="1" angle="30"/>
            <translate x="1" y="0.4" z="-0.6"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.3, 0.6, 0.3"/>
        </bsdf>
    </shape>

    <emitter type="directional">
        <vector name="direction" value="1, -2, -0.7"/>
        <rgb name="irradiance" value="3, 2.8, 2.4"/>
    </emitter>
    <emitter type="directional">
        <rgb name="irradiance" value="0.2, 0.3, 0.5"/>
        <transform name="to_world">
            <lookat origin="0, 0, 0" target="-0.5, -1, 1"/>
        </transform>
    </emitter>
</scene>
