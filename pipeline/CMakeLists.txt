# pipeline: the import as a library: logs decoded, analysed and stored as matches (`kickscope import`, `demo`).
kickscope_library(kickscope_pipeline pipeline DEPS kickscope_importers kickscope_analyzer kickscope_platform Threads::Threads)
target_compile_definitions(kickscope_pipeline PRIVATE KICKSCOPE_VERSION="${PROJECT_VERSION}")
kickscope_pgo(kickscope_pipeline)
