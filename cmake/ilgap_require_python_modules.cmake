# Fails the configuration, naming the interpreter and the module, when the
# Python the module is built for cannot import what it needs at run time.
function(ilgap_require_python_modules)
  foreach(module IN LISTS ARGN)
    execute_process(COMMAND ${Python3_EXECUTABLE} -c "import ${module}"
                    RESULT_VARIABLE status OUTPUT_QUIET ERROR_QUIET)
    if(NOT status EQUAL 0)
      message(FATAL_ERROR "ilgap: ${Python3_EXECUTABLE} cannot import ${module}. "
              "Pass -DPython3_EXECUTABLE=<a python3 that has it> (Debian's /usr/bin/python3 "
              "after scripts/setup.sh), or -DILGAP_WITH_PYTHON=OFF.")
    endif()
  endforeach()
endfunction()
