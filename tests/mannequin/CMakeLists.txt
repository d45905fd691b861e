# The embedded default model (white-box: links the model area directly).
mvfit_add_test(test_mannequin SOURCES test_mannequin.cpp LIBS mvfit_model INTERNAL TIMEOUT 120)
