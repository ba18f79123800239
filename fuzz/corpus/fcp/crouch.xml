<?xml version="1.0" encoding="utf-8"?>
<!-- KME test fixture (Apache-2.0): an FC Portugal slot behavior written for KME from the format's facts -->
<behavior description="Crouch and rise, arms out" auto_head="0">
    <slot delta="0.8">    <!-- crouch -->
        <move id="6" angle="45"/>   <!-- hips flexed -->
        <move id="7" angle="45"/>
        <move id="8" angle="-90"/>  <!-- knees bent -->
        <move id="9" angle="-90"/>
        <move id="10" angle="45"/>  <!-- feet level -->
        <move id="11" angle="45"/>
        <move id="16" angle="25"/>  <!-- arms out, both sides alike -->
        <move id="17" angle="25"/>
    </slot>
    <slot delta="0.4">
    </slot>
    <slot delta="1.2">    <!-- rise -->
        <move id="6" angle="0"/>
        <move id="7" angle="0"/>
        <move id="8" angle="-10"/>
        <move id="8" angle="0"/>
        <move id="9" angle="0"/>
        <move id="10" angle="0"/>
        <move id="11" angle="0"/>
        <move id="16" angle="0"/>
        <move id="17" angle="0"/>
    </slot>
</behavior>
