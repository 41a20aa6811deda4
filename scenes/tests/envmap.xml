<?xml version="1.0" encoding="utf-8"?>
<!-- An environment map (scenes/tests/sky_small.exr, 64x32, made by scenes/tools/make_sky.py:
     a blue sky, a dark ground and a bright sun blob) turned by to_world and scaled, over a
     diffuse ball and a glossy one on a floor: soft sky light, the sun's shadows and its
     highlight on the glossy ball. -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="4"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="50"/>
        <transform name="to_world">
            <lookat origin="0, 2.2, 5" target="0, 0.4, 0" up="0, 1, 0"/>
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
            <rgb name="reflectance" value="0.5, 0.5, 0.45"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="-0.9, 0.7, 0"/>
        <float name="radius" value="0.7"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.7, 0.35, 0.2"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="0.9, 0.7, 0"/>
        <float name="radius" value="0.7"/>
        <bsdf type="roughconductor">
            <float name="alpha" value="0.15"/>
            <string name="material" value="Cu"/>
        </bsdf>
    </shape>

    <emitter type="envmap">
        <string name="filename" value="sky_small.exr"/>
        <float name="scale" value="0.8"/>
        <transform name="to_world">
            <rotate y="1" angle="150"/>
        </transform>
    </emitter>
</scene>
