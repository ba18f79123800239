<?xml version="1.0" encoding="utf-8"?>
<!-- KME test fixture (Apache-2.0): every FC Portugal joint id once, each angle its id + 1 degrees -->
<behavior description="Each id moved" auto_head="1">
    <slot delta="0.02">
        <move id="0" angle="1"/> <move id="1" angle="2"/> <move id="2" angle="3"/> <move id="3" angle="4"/>
        <move id="4" angle="5"/> <move id="5" angle="6"/> <move id="6" angle="7"/> <move id="7" angle="8"/>
        <move id="8" angle="9"/> <move id="9" angle="10"/> <move id="10" angle="11"/> <move id="11" angle="12"/>
        <move id="12" angle="13"/> <move id="13" angle="14"/> <move id="14" angle="15"/> <move id="15" angle="16"/>
        <move id="16" angle="17"/> <move id="17" angle="18"/> <move id="18" angle="19"/> <move id="19" angle="20"/>
        <move id="20" angle="21"/> <move id="21" angle="22"/> <move id="22" angle="23"/> <move id="23" angle="24"/>
    </slot>
</behavior>
