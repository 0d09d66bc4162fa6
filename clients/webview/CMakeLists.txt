# jointflow-webview: serves a page on localhost that plots every joint's angle live (uPlot, over
# Server-Sent Events). Needs the DDS services' library and cpp-httplib (Debian libcpp-httplib-dev:
# httplib.h declares, libcpp-httplib.so implements, and the header must be compiled with the same
# CPPHTTPLIB_*_SUPPORT defines as the library, which its pkg-config file gives).
# The chart library is not built here: scripts/install-web-deps.sh installs uPlot (version locked
# in package-lock.json) with npm into JOINTFLOW_WEBVIEW_DEPS; the executable serves its files from
# there (--assets overrides the compiled-in default).
set(JOINTFLOW_WEBVIEW_DEPS ${CMAKE_SOURCE_DIR}/.deps/webview CACHE PATH
    "Where scripts/install-web-deps.sh installs the web view's npm packages")

if(NOT (JOINTFLOW_BUILD_DDS AND TARGET jointflow_svc_dds))
  return()
endif()

find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(JF_HTTPLIB QUIET IMPORTED_TARGET cpp-httplib)
endif()
if(JF_HTTPLIB_FOUND)
  set(jf_httplib_target PkgConfig::JF_HTTPLIB)
else()
  # No pkg-config file: a header-only copy of httplib.h (it then needs only pthreads).
  find_path(JF_HTTPLIB_INCLUDE_DIR httplib.h)
  if(NOT JF_HTTPLIB_INCLUDE_DIR)
    message(STATUS "clients/webview: cpp-httplib not found (apt-get install libcpp-httplib-dev): "
                   "jointflow-webview is not built")
    return()
  endif()
  find_package(Threads REQUIRED)
  add_library(jf_httplib_headers INTERFACE)
  target_include_directories(jf_httplib_headers SYSTEM INTERFACE ${JF_HTTPLIB_INCLUDE_DIR})
  target_link_libraries(jf_httplib_headers INTERFACE Threads::Threads)
  set(jf_httplib_target jf_httplib_headers)
endif()

add_executable(jointflow-webview main.cpp)
target_link_libraries(jointflow-webview PRIVATE jointflow_svc_dds ${jf_httplib_target})
target_compile_options(jointflow-webview PRIVATE ${JOINTFLOW_WARNINGS})
target_compile_definitions(jointflow-webview PRIVATE
  JOINTFLOW_WEBVIEW_ASSETS="${JOINTFLOW_WEBVIEW_DEPS}/node_modules/uplot/dist"
  JOINTFLOW_WEBVIEW_PAGE="${CMAKE_CURRENT_SOURCE_DIR}/index.html")
install(TARGETS jointflow-webview RUNTIME DESTINATION bin)
