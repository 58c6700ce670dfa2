# Image-guided contact (issue 12 item 4): the pure step function, and the lockstep closed loop
# (MuJoCo plant, control core, B-mode simulator) on the plane and the brain dome, and the image
# measure it decides on (the central echo fraction) on rendered frames.
ius_us_test(test_us_contact_step SOURCES test_contact_step.cpp LIBS ius_us_contact)
ius_us_test(test_us_contact_closed_loop SOURCES test_contact_closed_loop.cpp
            LIBS ius_us_contact ius_ultrasound_sim ius_us_confidence ius_procedure LABELS integration)
ius_us_test(test_us_contact_measure SOURCES test_contact_measure.cpp
            LIBS ius_us_contact ius_ultrasound_sim)
