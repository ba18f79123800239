# kme_hardware_backend(NAME TARGET): a hardware backend kme-server finds by name. TARGET is a
# library defining register_<NAME>_backend(HardwareRegistry&); server/hardware collects them all
# (the runtime's sim backend and the real-hardware ones) into builtin_backends.inc.
set_property(GLOBAL PROPERTY KME_HARDWARE_BACKENDS "")
set_property(GLOBAL PROPERTY KME_HARDWARE_BACKEND_TARGETS "")
function(kme_hardware_backend name target)
  set_property(GLOBAL APPEND PROPERTY KME_HARDWARE_BACKENDS ${name})
  set_property(GLOBAL APPEND PROPERTY KME_HARDWARE_BACKEND_TARGETS ${target})
endfunction()
