# The shipped controller plugins. Each is a MODULE library named <name>.so with one exported C entry
# point; they build against the SDK exactly as an out-of-tree plugin does (see docs/controllers.md, "Writing a controller").
function(hb_add_controller name)
  add_library(${name} MODULE ${name}.cc)
  target_link_libraries(${name} PRIVATE hummingbird::sdk hummingbird::core)
  target_compile_options(${name} PRIVATE ${HB_WARNINGS})
  set_target_properties(${name} PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/plugins)
  install(TARGETS ${name} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/hummingbird/plugins)
endfunction()

hb_add_controller(hover_feedforward)
hb_add_controller(pd_hover)
hb_add_controller(lqr_hover)
hb_add_controller(se3_tracking)
