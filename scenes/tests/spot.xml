<?xml version="1.0" encoding="utf-8"?>
<!-- Two spot lights on a floor with a ball: a wide one with a long linear falloff
     (cutoff_angle 40, beam_width 15) aimed by a lookat, and one with Mitsuba's default
     angles (20 and 15 degrees) whose to_world also scales, which bends its cone. -->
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
        <point name="center" value="0.3, 0.5, 0.2"/>
        <float name="radius" value="0.5"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.2, 0.4, 0.7"/>
        </bsdf>
    </shape>

    <emitter type="spot">
        <rgb name="intensity" value="14, 12, 9"/>
        <float name="cutoff_angle" value="40"/>
        <float name="beam_width" value="15"/>
        <transform name="to_world">
            <lookat origin="-2, 3, 1" target="0.2, 0, -0.3"/>
        </transform>
    </emitter>
    <emitter type="spot">
        <rgb name="intensity" value="3, 6, 10"/>
        <transform name="to_world">
            <scale x="1.5" y="1" z="1"/>
            <lookat origin="1.5, 2.5, -1" target="1.2, 0, 1"/>
        </transform>
    </emitter>
</scene>
