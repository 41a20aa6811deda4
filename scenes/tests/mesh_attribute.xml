<?xml version="1.0" encoding="utf-8"?>
<!-- Mesh attributes as textures (mesh_attribute): three copies of a painted PLY ball, one
     diffuse with its vertex colours (interpolated over each triangle), one two-sided
     diffuse with its face colours (one per triangle) scaled by 0.9, one rough aluminium
     whose specular reflectance is the vertex colour; on a checkerboard floor, under a square
     light and a sky. -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="5"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="38"/>
        <transform name="to_world">
            <lookat origin="0, 2.0, 5.0" target="0, 0.55, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="64"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="80"/>
            <integer name="height" value="64"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <shape type="rectangle">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <scale value="3"/>
        </transform>
        <bsdf type="diffuse">
            <texture type="checkerboard" name="reflectance">
                <rgb name="color0" value="0.5, 0.5, 0.45"/>
                <rgb name="color1" value="0.25, 0.25, 0.3"/>
                <transform name="to_uv">
                    <scale x="6" y="6"/>
                </transform>
            </texture>
        </bsdf>
    </shape>

    <shape type="ply">
        <string name="filename" value="meshes/painted.ply"/>
        <transform name="to_world">
            <scale value="0.6"/>
            <rotate y="1" angle="30"/>
            <translate x="-1.45" y="0.62" z="-0.3"/>
        </transform>
        <bsdf type="diffuse">
            <texture type="mesh_attribute" name="reflectance">
                <string name="name" value="vertex_color"/>
            </texture>
        </bsdf>
    </shape>

    <shape type="ply">
        <string name="filename" value="meshes/painted.ply"/>
        <transform name="to_world">
            <scale value="0.6"/>
            <rotate x="1" angle="40"/>
            <translate x="0" y="0.62" z="-0.8"/>
        </transform>
        <bsdf type="twosided">
            <bsdf type="diffuse">
                <texture type="mesh_attribute" name="reflectance">
                    <string name="name" value="face_color"/>
                    <float name="scale" value="0.9"/>
                </texture>
            </bsdf>
        </bsdf>
    </shape>

    <shape type="ply">
        <string name="filename" value="meshes/painted.ply"/>
        <transform name="to_world">
            <scale value="0.6"/>
            <rotate y="1" angle="-50"/>
            <translate x="1.45" y="0.62" z="-0.2"/>
        </transform>
        <bsdf type="roughconductor">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.25"/>
            <string name="material" value="Al"/>
            <texture type="mesh_attribute" name="specular_reflectance">
                <string name="name" value="vertex_color"/>
            </texture>
        </bsdf>
    </shape>

    <shape type="rectangle">
        <transform name="to_world">
            <rotate x="1" angle="90"/>
            <scale value="0.8"/>
            <translate x="0.6" y="4.2" z="0.8"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="11, 10.5, 10"/>
        </emitter>
    </shape>
    <emitter type="constant">
        <rgb name="radiance" value="0.35, 0.38, 0.45"/>
    </emitter>
</scene>
