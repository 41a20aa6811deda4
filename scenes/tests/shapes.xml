<?xml version="1.0" encoding="utf-8"?>
<!-- The shapes read from Mitsuba's formats: two meshes of one serialized file (a vase with
     normals and uv, a twisted prism whose normals Mitsuba computes), a version-3 serialized
     prism, a cylinder (p0, p1, radius) and an emitting one seen from outside, and a PLY
     blob whose colour attributes are kept (not shown yet), on a floor under a dim sky. -->
<scene version="3.0.0">
    <path value="meshes"/>
    <integrator type="path">
        <integer name="max_depth" value="4"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 1.6, 4.2" target="0, 0.45, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="48"/>
            <integer name="height" value="32"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <emitter type="constant"><rgb name="radiance" value="0.12, 0.14, 0.2"/></emitter>
    <shape type="cylinder">
        <float name="radius" value="0.08"/>
        <point name="p0" x="-1.6" y="1.4" z="-0.8"/>
        <point name="p1" x="1.6" y="1.5" z="-0.6"/>
        <emitter type="area"><rgb name="radiance" value="9, 8, 6"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="4"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.45"/></bsdf>
    </shape>
    <shape type="serialized">
        <string name="filename" value="turned.serialized"/>
        <transform name="to_world"><rotate x="1" angle="-90"/><translate x="-0.9" z="0.2"/></transform>
        <bsdf type="plastic"><rgb name="diffuse_reflectance" value="0.7, 0.3, 0.1"/></bsdf>
    </shape>
    <shape type="serialized">
        <string name="filename" value="turned.serialized"/>
        <integer name="shape_index" value="1"/>
        <transform name="to_world"><rotate x="1" angle="-90"/><translate x="0.1" z="-0.3"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.5, 0.7"/></bsdf>
    </shape>
    <shape type="serialized">
        <string name="filename" value="prism_v3.serialized"/>
        <transform name="to_world"><scale value="0.6"/><rotate x="1" angle="-90"/>
            <translate x="1.3" z="-0.7"/></transform>
        <bsdf type="roughconductor"><string name="material" value="Cu"/>
            <string name="distribution" value="ggx"/><float name="alpha" value="0.25"/></bsdf>
    </shape>
    <shape type="cylinder">
        <float name="radius" value="0.25"/>
        <transform name="to_world"><rotate x="1" angle="-90"/><translate x="0.95" z="0.45"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.7, 0.2"/></bsdf>
    </shape>
    <shape type="ply">
        <string name="filename" value="blob.ply"/>
        <transform name="to_world"><scale value="0.3"/><translate x="-0.1" y="0.3" z="0.8"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.6"/></bsdf>
    </shape>
</scene>
