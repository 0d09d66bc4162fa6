# Headless-Chromium tests of the HTML/SVG outputs. The test itself skips (exit 77) when chromium
# is not installed; the helpers below are plain C++ (png_check needs zlib, zlib1g-dev).
find_package(ZLIB)
if(NOT ZLIB_FOUND)
  message(WARNING "zlib (zlib1g-dev) not found: browser tests are not built")
  return()
endif()

add_executable(jf_png_check png_check.cpp)
target_link_libraries(jf_png_check PRIVATE ZLIB::ZLIB)
add_executable(jf_make_plot_fixtures make_plot_fixtures.cpp)

if(TARGET jointflow-eval)
  add_test(NAME browser_eval_plots
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/eval_plots_browser_test.sh
                   $<TARGET_FILE:jointflow-eval> $<TARGET_FILE:jf_make_plot_fixtures>
                   $<TARGET_FILE:jf_png_check> ${CMAKE_CURRENT_BINARY_DIR}/eval_plots)
  set_tests_properties(browser_eval_plots PROPERTIES SKIP_RETURN_CODE 77 LABELS browser TIMEOUT 600)
endif()

# Live web view (jointflow-webview): fitter + fusion + web view + a simulated gateway on DDS domain
# 52, the page driven in headless Chromium over the DevTools pipe (cdp_observe.cjs, Node built-ins).
# Skips (77) when chromium or node is absent, or uPlot cannot be installed (registry unreachable).
if(TARGET jointflow-webview AND TARGET jointflow-gateway AND TARGET jointflow-fitter AND TARGET jointflow-fusion)
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/webview-test.pbtxt.in ${CMAKE_CURRENT_BINARY_DIR}/webview-test.pbtxt @ONLY)
  add_test(NAME browser_webview_live
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/webview_browser_test.sh ${CMAKE_BINARY_DIR}/bin
                   ${CMAKE_CURRENT_BINARY_DIR}/webview-test.pbtxt $<TARGET_FILE:jf_png_check>
                   ${CMAKE_CURRENT_BINARY_DIR}/webview ${CMAKE_SOURCE_DIR} ${JOINTFLOW_WEBVIEW_DEPS})
  set_tests_properties(browser_webview_live PROPERTIES SKIP_RETURN_CODE 77 LABELS "browser;integration"
                       TIMEOUT 180 RUN_SERIAL TRUE)
endif()
