# platform: what the process asks of the operating system beyond files: memory in huge pages, the phase trace
# on stderr (KICKSCOPE_TRACE). Linked by importers, analyzer and pipeline; keeps core free of system calls and I/O.
kickscope_library(kickscope_platform platform)
