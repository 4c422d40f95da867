# The dependency rule of docs ARCHITECTURE.md, in one place: which plantkit modules each module may
# link and include. Arrows point only up this list; plantkit_add_library refuses a DEPS entry that
# is not allowed, the per-module test binaries link only these, and the module_layers test scans
# every #include of a module and of its tests against the same table.
set(PLANTKIT_MODULES data_formats geometry acquisition fitting reconstruct modeling pipeline)
set(PLANTKIT_LAYER_data_formats "")
set(PLANTKIT_LAYER_geometry data_formats)
set(PLANTKIT_LAYER_acquisition data_formats geometry)
set(PLANTKIT_LAYER_fitting data_formats)
set(PLANTKIT_LAYER_reconstruct data_formats geometry)
set(PLANTKIT_LAYER_modeling data_formats geometry)
set(PLANTKIT_LAYER_pipeline data_formats geometry acquisition fitting reconstruct modeling)
