# include()d by the install tests' scripts: WORK_DIR, a fresh folder under $TMPDIR (else /tmp)
# named after WORK_DIR_NAME, its real path, and fail(text), which removes it before failing.
if(DEFINED ENV{TMPDIR} AND IS_DIRECTORY "$ENV{TMPDIR}")
  set(tmp "$ENV{TMPDIR}")
else()
  set(tmp /tmp)
endif()
execute_process(COMMAND mktemp -d "${tmp}/${WORK_DIR_NAME}.XXXXXX"
                OUTPUT_VARIABLE WORK_DIR OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "mktemp -d in ${tmp} failed")
endif()
file(REAL_PATH "${WORK_DIR}" WORK_DIR)

macro(fail text)
  file(REMOVE_RECURSE ${WORK_DIR})
  message(FATAL_ERROR "${text}")
endmacro()
