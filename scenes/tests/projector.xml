<?xml version="1.0" encoding="utf-8"?>
<!-- Lights shaped by images: a projector showing a slide (a 24x16 BMP: aspect 1.5, its field
     of view along x), a projector of a constant colour (its field of view along y, the
     square of a colour), and a spot light whose texture is a cookie of rings and a bar;
     a ball, a floor and a back wall, a dim sky. Every light is a delta light: light
     sampling alone finds it. -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="3"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world">
            <lookat origin="0, 2.2, 5.5" target="0, 0.6, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="64"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="64"/>
            <integer name="height" value="48"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <emitter type="projector">
        <float name="fov" value="40"/>
        <float name="scale" value="16"/>
        <texture type="bitmap" name="irradiance">
            <string name="filename" value="textures/slide.bmp"/>
        </texture>
        <transform name="to_world">
            <lookat origin="-1.5, 2.5, 3" target="0, 0.5, 0" up="0, 1, 0"/>
        </transform>
    </emitter>
    <emitter type="projector">
        <float name="fov" value="25"/>
        <string name="fov_axis" value="y"/>
        <float name="scale" value="30"/>
        <rgb name="irradiance" value="0.8, 0.5, 0.3"/>
        <transform name="to_world">
            <lookat origin="2.5, 3, 2" target="-1, 0, -1.2" up="0, 1, 0"/>
        </transform>
    </emitter>
    <emitter type="spot">
        <rgb name="intensity" value="60, 56, 52"/>
        <float name="cutoff_angle" value="30"/>
        <float name="beam_width" value="20"/>
        <texture type="bitmap" name="texture">
            <string name="filename" value="textures/cookie.png"/>
        </texture>
        <transform name="to_world">
            <lookat origin="0.5, 3.5, 0.5" target="-0.8, 0, -0.5" up="0, 0, -1"/>
        </transform>
    </emitter>
    <emitter type="constant">
        <rgb name="radiance" value="0.05"/>
    </emitter>

    <shape type="sphere">
        <point name="center" x="0.6" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.7"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="3"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.6"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="3"/>
            <translate y="2" z="-2"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.5, 0.5, 0.55"/>
        </bsdf>
    </shape>
</scene>
