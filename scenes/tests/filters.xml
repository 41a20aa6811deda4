<?xml version="1.0" encoding="utf-8"?>
<!-- The edges of filter_edges.xml under another reconstruction filter, $rfilter (default
     mitchell; references: filters_tent, filters_mitchell, filters_lanczos). -->
<scene version="3.0.0">
    <default name="rfilter" value="mitchell"/>
    <integrator type="path">
        <integer name="max_depth" value="3"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="64"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="48"/>
            <integer name="height" value="48"/>
            <rfilter type="$rfilter"/>
        </film>
    </sensor>

    <include filename="include/filter_edges_objects.xml"/>
</scene>
