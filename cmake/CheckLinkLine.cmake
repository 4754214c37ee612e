# cmake -DLINK_TXT=<file> -DFORBIDDEN=<regex> -P CheckLinkLine.cmake
# Fails when the link command in LINK_TXT (a Makefile generator's link.txt) names anything that
# matches FORBIDDEN (lower case): the check that a program's link line names no solver library,
# not merely that the linker dropped the unused ones (ldd would show that).
file(READ "${LINK_TXT}" line)
string(TOLOWER "${line}" lower)
string(REGEX MATCHALL "[^ \n]*(${FORBIDDEN})[^ \n]*" found "${lower}")
if(found)
  message(FATAL_ERROR "${LINK_TXT} names ${found}")
endif()
message(STATUS "${LINK_TXT}: nothing matching ${FORBIDDEN}")
