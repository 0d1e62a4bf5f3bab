es_add_test(test_eval SOURCES test_association.cpp test_alignment.cpp test_metrics.cpp test_evaluate.cpp
            test_tables.cpp test_plot.cpp DEPS es_eval)
# The paper's published estimates against ECD ground truth; skipped when ../shared/ is absent.
es_add_test(test_eval_fixtures SOURCES test_fixtures.cpp DEPS es_eval)
es_add_test(test_eval_cli SOURCES test_cli.cpp DEPS es_eval)
if(TARGET es-eval)
  add_dependencies(test_eval_cli es-eval)
endif()
