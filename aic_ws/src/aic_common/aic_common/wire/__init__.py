"""The wire format and the stamps: serialized per-tick messages without rclpy (cdr_codec), pairing of
inputs by stamp and the once-per-tick rule (sync). No rclpy."""
