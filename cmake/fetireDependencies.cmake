# Finds fetire's dependencies (DESIGN.md §1) and links them into a target.
# Used by the build tree and, installed beside fetireConfig.cmake, by consumers.
include(CMakeFindDependencyMacro)
find_dependency(Eigen3 3.4 NO_MODULE)
find_dependency(SUNDIALS)
find_dependency(Spectra)
find_dependency(nlohmann_json)
find_dependency(PkgConfig)
find_dependency(Threads)  # element evaluation on all cores (core/parallel.hpp)
# KLU's METIS ordering goes through CHOLMOD (core/klu_solver.hpp); SuiteSparse comes with
# SUNDIALS' KLU, CHOLMOD is linked by name.
find_library(FETIRE_CHOLMOD_LIBRARY NAMES cholmod REQUIRED)
if(NOT TARGET PkgConfig::IPOPT)
  pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET GLOBAL ipopt)
endif()

function(fetire_link_dependencies target)
  target_link_libraries(${target} INTERFACE
    Eigen3::Eigen
    SUNDIALS::ida_shared SUNDIALS::cvode_shared SUNDIALS::arkode_shared
    SUNDIALS::kinsol_shared SUNDIALS::nvecserial_shared
    SUNDIALS::sunmatrixsparse_shared SUNDIALS::sunlinsolklu_shared
    ${FETIRE_CHOLMOD_LIBRARY}
    PkgConfig::IPOPT
    Spectra::Spectra
    nlohmann_json::nlohmann_json
    Threads::Threads)
endfunction()
