"""Human-facing views of plans and schedules: terminal tables and figures."""
