<?xml version="1.0" encoding="utf-8"?>
<!-- A textured room: a wooden plank floor (a bitmap, sRGB PNG), a checkerboard back wall,
     a plaster side wall, a tiled torus (a binary PLY mesh with normals and UVs) and a
     plain block, lit by a spot light from the left and by the sun through the open side
     and roof, under a dim sky. Images and mesh: scenes/tools/make_textured.py. -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="6"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="48"/>
        <transform name="to_world">
            <lookat origin="3.6, 3.4, 6.4" target="-0.2, 0.7, -0.6" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="64"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="256"/>
            <integer name="height" value="256"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <!-- the floor: planks, four times across -->
    <shape type="rectangle">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <scale value="3"/>
        </transform>
        <bsdf type="diffuse">
            <texture type="bitmap" name="reflectance">
                <string name="filename" value="textures/floor.png"/>
                <transform name="to_uv">
                    <scale x="2" y="4"/>
                </transform>
            </texture>
        </bsdf>
    </shape>
    <!-- the back wall: a checkerboard -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="3" y="1.6"/>
            <translate y="1.6" z="-3"/>
        </transform>
        <bsdf type="diffuse">
            <texture type="checkerboard" name="reflectance">
                <rgb name="color0" value="0.8, 0.78, 0.72"/>
                <rgb name="color1" value="0.55, 0.12, 0.1"/>
                <transform name="to_uv">
                    <scale x="8" y="4"/>
                </transform>
            </texture>
        </bsdf>
    </shape>
    <!-- the left wall: plaster -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="3" y="1.6"/>
            <rotate y="1" angle="90"/>
            <translate x="-3" y="1.6"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.7, 0.68, 0.6"/>
        </bsdf>
    </shape>
    <!-- a tiled torus standing on the floor -->
    <shape type="ply">
        <string name="filename" value="meshes/torus.ply"/>
        <transform name="to_world">
            <scale value="0.75"/>
            <rotate x="1" angle="70"/>
            <rotate y="1" angle="35"/>
            <translate x="-0.4" y="1.05" z="-0.8"/>
        </transform>
        <bsdf type="diffuse">
            <texture type="bitmap" name="reflectance">
                <string name="filename" value="textures/tiles.png"/>
                <transform name="to_uv">
                    <scale x="6" y="2"/>
                </transform>
            </texture>
        </bsdf>
    </shape>
    <!-- a plain block -->
    <shape type="cube">
        <transform name="to_world">
            <scale x="0.4" y="0.4" z="0.4"/>
            <rotate y="1" angle="20"/>
            <translate x="1.4" y="0.4" z="0.6"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.25, 0.45, 0.3"/>
        </bsdf>
    </shape>

    <!-- a spot light from the upper left front: a pool of warm light on the floor -->
    <emitter type="spot">
        <transform name="to_world">
            <lookat origin="-2.2, 3.4, 2.6" target="-1.1, 0, 0.4" up="0, 1, 0"/>
        </transform>
        <rgb name="intensity" value="60, 48, 30"/>
        <float name="cutoff_angle" value="25"/>
        <float name="beam_width" value="15"/>
    </emitter>
    <!-- the sun, low from the right -->
    <emitter type="directional">
        <vector name="direction" value="-1, -0.9, -0.45"/>
        <rgb name="irradiance" value="2.6, 2.4, 2.1"/>
    </emitter>
    <!-- a dim sky -->
    <emitter type="constant">
        <rgb name="radiance" value="0.12, 0.15, 0.2"/>
    </emitter>
</scene>
