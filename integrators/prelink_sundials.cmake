# cmake -P script (integrators/CMakeLists.txt): OUTPUT ← the OBJECTS linked (ld -r) with what
# they need from the ARCHIVES, every symbol the archives define made local (objcopy).
# Arguments: -DLD= -DNM= -DOBJCOPY= -DOUTPUT= -DOBJECTS=a.o;b.o -DARCHIVES=x.a;y.a
execute_process(COMMAND ${LD} -r -o ${OUTPUT}.tmp ${OBJECTS}
                        --start-group ${ARCHIVES} --end-group
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "ld -r failed (${rc})")
endif()
execute_process(COMMAND ${NM} -g --defined-only -j ${ARCHIVES}
                OUTPUT_VARIABLE symbols RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "nm failed (${rc})")
endif()
# nm also prints "member.o:" headers and blank lines between members: keep symbol names only.
string(REGEX REPLACE "[^\n]*:\n" "" symbols "${symbols}")
file(WRITE ${OUTPUT}.symbols "${symbols}")
execute_process(COMMAND ${OBJCOPY} --localize-symbols=${OUTPUT}.symbols ${OUTPUT}.tmp ${OUTPUT}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "objcopy failed (${rc})")
endif()
file(REMOVE ${OUTPUT}.tmp)
