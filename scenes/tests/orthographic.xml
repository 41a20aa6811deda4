<?xml version="1.0" encoding="utf-8"?>
<!-- An orthographic view (a scaled to_world sets its 3 x 2 extent) of two balls and a box on
     a floor, under a square light and a dim sky: parallel rays, no perspective. -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="4"/>
    </integrator>
    <sensor type="orthographic">
        <transform name="to_world">
            <scale x="1.5" y="1.5"/>
            <lookat origin="2, 2.5, 4" target="0, 0.3, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="48"/>
            <integer name="height" value="32"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <emitter type="constant"><rgb name="radiance" value="0.2, 0.22, 0.3"/></emitter>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.7"/><rotate x="1" angle="90"/><translate x="-0.5" y="3"/>
        </transform>
        <emitter type="area"><rgb name="radiance" value="10"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="4"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.5"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="-0.6" y="0.45" z="0.3"/><float name="radius" value="0.45"/>
        <bsdf type="plastic"><rgb name="diffuse_reflectance" value="0.6, 0.15, 0.1"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.7" y="0.3" z="0.6"/><float name="radius" value="0.3"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.6, 0.3"/></bsdf>
    </shape>
    <shape type="cube">
        <transform name="to_world">
            <scale value="0.35"/><rotate y="1" angle="30"/><translate x="0.2" y="0.35" z="-0.6"/>
        </transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.7, 0.3"/></bsdf>
    </shape>
</scene>
