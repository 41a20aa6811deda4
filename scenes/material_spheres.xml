<?xml version="1.0" encoding="utf-8"?>
<!-- Material spheres: under the sky, smooth plastic, rough plastic (GGX), rough glass and
     rough gold (a named conductor) on a ground plane, lit by an importance-sampled
     environment map: sky.exr, 256x128, made by tools/make_sky.py (a blue sky, and a sun
     30 degrees above the horizon at azimuth 290, to the left: 5 degrees wide, radiance 144). -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="8"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="38"/>
        <transform name="to_world">
            <lookat origin="0, 1.7, 7.4" target="0, 0.45, 0" up="0, 1, 0"/>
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

    <bsdf type="diffuse" id="ground">
        <rgb name="reflectance" value="0.42, 0.4, 0.36"/>
    </bsdf>
    <bsdf type="plastic" id="plastic">
        <rgb name="diffuse_reflectance" value="0.65, 0.1, 0.07"/>
        <float name="int_ior" value="1.5"/>
    </bsdf>
    <bsdf type="roughplastic" id="roughplastic">
        <string name="distribution" value="ggx"/>
        <float name="alpha" value="0.25"/>
        <rgb name="diffuse_reflectance" value="0.1, 0.3, 0.7"/>
    </bsdf>
    <bsdf type="roughdielectric" id="roughglass">
        <string name="distribution" value="ggx"/>
        <float name="alpha" value="0.15"/>
        <float name="int_ior" value="1.5"/>
    </bsdf>
    <bsdf type="roughconductor" id="gold">
        <string name="distribution" value="ggx"/>
        <float name="alpha" value="0.2"/>
        <string name="material" value="Au"/>
    </bsdf>

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="60"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <ref id="ground"/>
    </shape>
    <shape type="sphere">
        <point name="center" value="-1.8, 0.55, 0"/>
        <float name="radius" value="0.55"/>
        <ref id="plastic"/>
    </shape>
    <shape type="sphere">
        <point name="center" value="-0.6, 0.55, 0"/>
        <float name="radius" value="0.55"/>
        <ref id="roughplastic"/>
    </shape>
    <shape type="sphere">
        <point name="center" value="0.6, 0.55, 0"/>
        <float name="radius" value="0.55"/>
        <ref id="roughglass"/>
    </shape>
    <shape type="sphere">
        <point name="center" value="1.8, 0.55, 0"/>
        <float name="radius" value="0.55"/>
        <ref id="gold"/>
    </shape>

    <emitter type="envmap">
        <string name="filename" value="sky.exr"/>
    </emitter>
</scene>
