<?xml version="1.0" encoding="utf-8"?>
<!-- A blend with a smooth mirror (blendbsdf of a rough plastic and a gold conductor, weight
     0.5) on a ball that sees only a square light and a sky: every path leaves the ball after
     one bounce, so its image is exactly the mixture of the images of its two parts,
     0.5 · (plastic + gold). -D part=plastic or part=gold renders a part alone (their Mitsuba
     3 references make the mixture that the blend must match; Mitsuba 3's own blend weighs a
     mirror sample with the plastic's value at it, and renders the blend too dark). -->
<scene version="3.0.0">
    <default name="part" value="blend"/>
    <integrator type="path">
        <integer name="max_depth" value="3"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="30"/>
        <transform name="to_world">
            <lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="64"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="48"/>
            <integer name="height" value="48"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <bsdf type="roughplastic" id="plastic">
        <string name="distribution" value="ggx"/>
        <float name="alpha" value="0.3"/>
        <rgb name="diffuse_reflectance" value="0.05, 0.1, 0.35"/>
    </bsdf>
    <bsdf type="conductor" id="gold">
        <string name="material" value="Au"/>
    </bsdf>
    <bsdf type="blendbsdf" id="blend">
        <float name="weight" value="0.5"/>
        <ref id="plastic"/>
        <ref id="gold"/>
    </bsdf>

    <shape type="sphere">
        <ref id="$part"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.5"/>
            <rotate x="1" angle="60"/>
            <translate x="1" y="3" z="2"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="20, 19, 18"/>
        </emitter>
    </shape>
    <emitter type="constant">
        <rgb name="radiance" value="0.3, 0.4, 0.5"/>
    </emitter>
</scene>
