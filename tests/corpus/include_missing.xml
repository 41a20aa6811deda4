<?xml version="1.0" encoding="utf-8"?>
<scene version="3.0.0">
    <sensor type="perspective"/>
    <include filename="parts/does_not_exist.xml"/>
</scene>
