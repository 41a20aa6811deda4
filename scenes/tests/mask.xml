<?xml version="1.0" encoding="utf-8"?>
<!-- Opacity masks (mask): a leafy quad whose opacity is a bitmap (opaque leaves with soft
     edges, a band of half opacity, clear elsewhere) around a two-sided diffuse, and a ball
     of smooth plastic at opacity 0.35, before a back wall and over a floor; a square light
     and a sky. max_depth 5 counts the null interactions as Mitsuba does: light through
     two layers of the ball is cut where the depth runs out, in both renderers. -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="5"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 1.6, 5" target="0, 0.9, 0" up="0, 1, 0"/>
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

    <bsdf type="mask" id="leaves">
        <texture type="bitmap" name="opacity">
            <string name="filename" value="textures/leaves.png"/>
        </texture>
        <bsdf type="twosided">
            <bsdf type="diffuse">
                <rgb name="reflectance" value="0.25, 0.6, 0.15"/>
            </bsdf>
        </bsdf>
    </bsdf>
    <bsdf type="mask" id="veil">
        <float name="opacity" value="0.35"/>
        <bsdf type="plastic">
            <rgb name="diffuse_reflectance" value="0.7, 0.2, 0.1"/>
        </bsdf>
    </bsdf>

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="1.1"/>
            <rotate y="1" angle="20"/>
            <translate x="-0.3" y="1.15" z="0"/>
        </transform>
        <ref id="leaves"/>
    </shape>
    <shape type="sphere">
        <point name="center" x="1.3" y="0.55" z="0.9"/>
        <float name="radius" value="0.55"/>
        <ref id="veil"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="3"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.5, 0.5, 0.45"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="3"/>
            <translate y="2" z="-1.5"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.2, 0.3, 0.6"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.9"/>
            <rotate x="1" angle="90"/>
            <translate x="0.5" y="3.5" z="1.5"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="7, 6.7, 6.4"/>
        </emitter>
    </shape>
    <emitter type="constant">
        <rgb name="radiance" value="0.25, 0.27, 0.3"/>
    </emitter>
</scene>
