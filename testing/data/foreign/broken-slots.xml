<?xml version="1.0" encoding="utf-8"?>
<!-- KME test fixture (Apache-2.0): an FC Portugal slot behavior with one fault a line -->
<behavior description="Faults">
    <slot delta="0">
        <move id="6" angle="10"/>
    </slot>
    <slot>
        <move id="6" angle="10"/>
    </slot>
    <pose delta="0.5"/>
    <slot delta="0.5">
        <move id="24" angle="10"/>
        <move id="six" angle="10"/>
        <move id="7" angle="nan"/>
        <move angle="3"/>
        <target id="8" angle="-20"/>
        <move id="9.0" angle="-20"/>
        <move id="10" angle="1e3"/>
    </slot>
</behavior>
