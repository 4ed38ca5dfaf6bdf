"""What a learned policy flies through, without Gymnasium (``ateks run`` never imports it): the
observation's layout (``layout``), where a leg goes and when it ends (``legs``), the stand-in
behavior a policy acts through (``stand_in``) and ONNX policies (``onnx_policy``). ``ateks.gym``
builds its environments on them; the ``learned_policy`` behavior flies a model with them."""
