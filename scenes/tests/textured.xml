<?xml version="1.0" encoding="utf-8"?>
<!-- Textures and mesh UVs against Mitsuba 3: a checkerboard floor (to_uv scale), the grid
     image (sRGB PNG) on a binary PLY pyramid with UVs, on an OBJ box with vt (mirror wrap,
     rotated to_uv), on an ASCII PLY wedge with normals and s/t coordinates (raw), on a
     sphere (nearest filter) and on a disk (its polar uv, clamp). Under a square light and a
     dim sky. Meshes and image: scenes/tools/make_textured.py. -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="6"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world">
            <lookat origin="0, 3.2, 5.4" target="0, 0.4, 0" up="0, 1, 0"/>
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

    <texture type="bitmap" id="grid">
        <string name="filename" value="textures/grid.png"/>
    </texture>

    <shape type="rectangle">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <scale value="3.5"/>
        </transform>
        <bsdf type="diffuse">
            <texture type="checkerboard" name="reflectance">
                <rgb name="color0" value="0.75, 0.7, 0.6"/>
                <rgb name="color1" value="0.15, 0.2, 0.3"/>
                <transform name="to_uv">
                    <scale x="6" y="6"/>
                </transform>
            </texture>
        </bsdf>
    </shape>

    <shape type="ply">
        <string name="filename" value="meshes/pyramid.ply"/>
        <transform name="to_world">
            <rotate y="1" angle="30"/>
            <translate x="-1.5" z="-0.3"/>
        </transform>
        <bsdf type="diffuse">
            <ref id="grid" name="reflectance"/>
        </bsdf>
    </shape>

    <shape type="obj">
        <string name="filename" value="meshes/box.obj"/>
        <transform name="to_world">
            <scale value="1.1"/>
            <rotate y="1" angle="-25"/>
            <translate x="1.4" y="0.55" z="-0.2"/>
        </transform>
        <bsdf type="diffuse">
            <texture type="bitmap" name="reflectance">
                <string name="filename" value="textures/grid.png"/>
                <string name="wrap_mode" value="mirror"/>
                <transform name="to_uv">
                    <rotate z="1" angle="30"/>
                    <scale x="1.6" y="1.6"/>
                </transform>
            </texture>
        </bsdf>
    </shape>

    <shape type="ply">
        <string name="filename" value="meshes/wedge.ply"/>
        <transform name="to_world">
            <scale value="0.6"/>
            <translate x="0.1" z="1.5"/>
        </transform>
        <bsdf type="diffuse">
            <texture type="bitmap" name="reflectance">
                <string name="filename" value="textures/grid.png"/>
                <boolean name="raw" value="true"/>
            </texture>
        </bsdf>
    </shape>

    <shape type="sphere">
        <float name="radius" value="0.7"/>
        <transform name="to_world">
            <rotate x="1" angle="-60"/>
            <translate y="0.7" z="-0.6"/>
        </transform>
        <bsdf type="diffuse">
            <texture type="bitmap" name="reflectance">
                <string name="filename" value="textures/grid.png"/>
                <string name="filter_type" value="nearest"/>
            </texture>
        </bsdf>
    </shape>

    <shape type="disk">
        <transform name="to_world">
            <scale value="0.8"/>
            <translate x="-0.4" y="1.6" z="-3"/>
        </transform>
        <bsdf type="diffuse">
            <texture type="bitmap" name="reflectance">
                <string name="filename" value="textures/grid.png"/>
                <string name="wrap_mode" value="clamp"/>
            </texture>
        </bsdf>
    </shape>

    <shape type="rectangle">
        <transform name="to_world">
            <rotate x="1" angle="90"/>
            <scale value="0.9"/>
            <translate x="0.5" y="4.5" z="0.5"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="9, 8.5, 8"/>
        </emitter>
    </shape>
    <emitter type="constant">
        <rgb name="radiance" value="0.15, 0.18, 0.22"/>
    </emitter>
</scene>
