# Writes one kernel source as a C++ raw string literal (called by pastel_embed_kernels).
file(READ ${INPUT} body)
file(WRITE ${OUTPUT} "namespace pastel::embedded {\nextern const char* const kernel_${IDENT};\nconst char* const kernel_${IDENT} = R\"PASTEL_CL(${body})PASTEL_CL\";\n}\n")
