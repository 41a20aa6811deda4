<?xml version="1.0" encoding="utf-8"?>
<!-- A closed room lit by a spot light and the sun: the sun (a directional light) comes in
     low through a window in the right wall and lays a bright patch on the floor and the
     back wall, a warm spot on the ceiling is aimed at a table on the left. Diffuse walls, a
     rough plastic ball and a rough copper panel. The held-out case of light selection:
     bench/light_selection.py, tests/test_light_selection_room.py. -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="5"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="75"/>
        <transform name="to_world">
            <lookat origin="0.1, 1.5, 1.95" target="-0.2, 0.6, -2" up="0, 1, 0"/>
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

    <bsdf type="diffuse" id="plaster">
        <rgb name="reflectance" value="0.7, 0.68, 0.64"/>
    </bsdf>

    <!-- floor (y = 0), ceiling (y = 2.5), back (z = -2), front (z = 2), left (x = -2) -->
    <shape type="rectangle">
        <transform name="to_world"><scale value="2"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.45, 0.35, 0.25"/></bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="2"/><rotate x="1" angle="90"/>
            <translate y="2.5"/></transform>
        <ref id="plaster"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="2" y="1.25"/><translate y="1.25" z="-2"/></transform>
        <ref id="plaster"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="2" y="1.25"/><rotate y="1" angle="180"/>
            <translate y="1.25" z="2"/></transform>
        <ref id="plaster"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="2" y="1.25"/><rotate y="1" angle="90"/>
            <translate x="-2" y="1.25"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.3, 0.45, 0.65"/></bsdf>
    </shape>
    <!-- the right wall (x = 2) around a window from z = -1.2 to 0.4, y = 0.9 to 2.1:
         below, above, behind and in front of it -->
    <shape type="rectangle">
        <transform name="to_world"><scale x="2" y="0.45"/><rotate y="1" angle="-90"/>
            <translate x="2" y="0.45"/></transform>
        <ref id="plaster"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="2" y="0.2"/><rotate y="1" angle="-90"/>
            <translate x="2" y="2.3"/></transform>
        <ref id="plaster"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.4" y="0.6"/><rotate y="1" angle="-90"/>
            <translate x="2" y="1.5" z="-1.6"/></transform>
        <ref id="plaster"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.8" y="0.6"/><rotate y="1" angle="-90"/>
            <translate x="2" y="1.5" z="1.2"/></transform>
        <ref id="plaster"/>
    </shape>

    <!-- a table under the spot, a ball, a copper panel on the back wall -->
    <shape type="cube">
        <transform name="to_world"><scale x="0.6" y="0.35" z="0.5"/>
            <translate x="-1.1" y="0.35" z="-0.9"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.6, 0.5, 0.35"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="0.6, 0.4, -0.6"/>
        <float name="radius" value="0.4"/>
        <bsdf type="roughplastic">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.2"/>
            <rgb name="diffuse_reflectance" value="0.7, 0.15, 0.1"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.6" y="0.45"/><translate x="-0.3" y="1.4" z="-1.98"/></transform>
        <bsdf type="roughconductor">
            <string name="material" value="Cu"/>
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.25"/>
        </bsdf>
    </shape>

    <emitter type="spot">
        <rgb name="intensity" value="9, 7, 4.5"/>
        <float name="cutoff_angle" value="30"/>
        <float name="beam_width" value="18"/>
        <transform name="to_world">
            <lookat origin="-1.0, 2.45, -0.6" target="-1.1, 0.7, -0.9"/>
        </transform>
    </emitter>
    <emitter type="directional">
        <vector name="direction" value="-1, -0.8, -0.25"/>
        <rgb name="irradiance" value="5, 4.6, 4"/>
    </emitter>
</scene>
