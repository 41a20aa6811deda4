<?xml version="1.0" encoding="utf-8"?>
<!-- Textures on the colours of every kind of BSDF against Mitsuba 3: a twosided plastic
     floor with the grid image as its diffuse_reflectance; a mirror (conductor, Al) sphere
     with a checkerboard specular_reflectance; a roughplastic sphere with the grid image as
     its diffuse_reflectance (nonlinear) and a checkerboard specular_reflectance; a rough
     metal sphere patched with four metals (eta and k from 2x2 OpenEXR images, nearest
     filter: Cu, Au / Ag, Al, the RGB values of renderer/bsdfs/conductors.py); a
     roughdielectric sphere with a checkerboard specular_transmittance; and a thindielectric
     pane with a checkerboard specular_transmittance and the grid as its
     specular_reflectance. Under a square light and a sky. -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="8"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="42"/>
        <transform name="to_world">
            <lookat origin="0, 2.6, 6" target="0, 0.6, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="64"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="96"/>
            <integer name="height" value="96"/>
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
        <bsdf type="twosided">
            <bsdf type="plastic">
                <texture type="bitmap" name="diffuse_reflectance">
                    <string name="filename" value="textures/grid.png"/>
                    <transform name="to_uv">
                        <scale x="3" y="3"/>
                    </transform>
                </texture>
            </bsdf>
        </bsdf>
    </shape>

    <shape type="sphere">
        <float name="radius" value="0.65"/>
        <transform name="to_world">
            <rotate x="1" angle="-70"/>
            <translate x="-1.55" y="0.65" z="-0.4"/>
        </transform>
        <bsdf type="conductor">
            <string name="material" value="Al"/>
            <texture type="checkerboard" name="specular_reflectance">
                <rgb name="color0" value="1, 0.78, 0.35"/>
                <rgb name="color1" value="0.9, 0.9, 0.95"/>
                <transform name="to_uv">
                    <scale x="8" y="4"/>
                </transform>
            </texture>
        </bsdf>
    </shape>

    <shape type="sphere">
        <float name="radius" value="0.65"/>
        <transform name="to_world">
            <rotate x="1" angle="-60"/>
            <rotate y="1" angle="40"/>
            <translate x="0" y="0.65" z="-0.9"/>
        </transform>
        <bsdf type="roughplastic">
            <float name="alpha" value="0.15"/>
            <string name="distribution" value="ggx"/>
            <boolean name="nonlinear" value="true"/>
            <ref id="grid" name="diffuse_reflectance"/>
            <texture type="checkerboard" name="specular_reflectance">
                <rgb name="color0" value="1, 1, 1"/>
                <rgb name="color1" value="0.2, 0.5, 1"/>
                <transform name="to_uv">
                    <scale x="6" y="3"/>
                </transform>
            </texture>
        </bsdf>
    </shape>

    <shape type="sphere">
        <float name="radius" value="0.6"/>
        <transform name="to_world">
            <rotate x="1" angle="-80"/>
            <translate x="1.55" y="0.6" z="-0.4"/>
        </transform>
        <bsdf type="roughconductor">
            <float name="alpha" value="0.25"/>
            <texture type="bitmap" name="eta">
                <string name="filename" value="textures/metal_eta.exr"/>
                <string name="filter_type" value="nearest"/>
                <transform name="to_uv">
                    <scale x="4" y="2"/>
                </transform>
            </texture>
            <texture type="bitmap" name="k">
                <string name="filename" value="textures/metal_k.exr"/>
                <string name="filter_type" value="nearest"/>
                <transform name="to_uv">
                    <scale x="4" y="2"/>
                </transform>
            </texture>
        </bsdf>
    </shape>

    <shape type="sphere">
        <float name="radius" value="0.45"/>
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <translate x="0.85" y="0.45" z="1.1"/>
        </transform>
        <bsdf type="roughdielectric">
            <float name="alpha" value="0.1"/>
            <float name="int_ior" value="1.5"/>
            <texture type="checkerboard" name="specular_transmittance">
                <rgb name="color0" value="1, 1, 1"/>
                <rgb name="color1" value="0.3, 0.85, 0.4"/>
                <transform name="to_uv">
                    <scale x="6" y="3"/>
                </transform>
            </texture>
        </bsdf>
    </shape>

    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.55" y="0.55"/>
            <rotate y="1" angle="25"/>
            <translate x="-0.85" y="0.56" z="1.0"/>
        </transform>
        <bsdf type="thindielectric">
            <ref id="grid" name="specular_reflectance"/>
            <texture type="checkerboard" name="specular_transmittance">
                <rgb name="color0" value="1, 0.4, 0.3"/>
                <rgb name="color1" value="0.35, 0.6, 1"/>
                <transform name="to_uv">
                    <scale x="4" y="4"/>
                </transform>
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
        <rgb name="radiance" value="0.3, 0.33, 0.38"/>
    </emitter>
</scene>
