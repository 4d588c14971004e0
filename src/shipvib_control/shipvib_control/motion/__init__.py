"""Measured motion records (MRU CSV) imported into a bag the platform can be driven from (``shipvib-motion``).

``record`` is the pure core (parsing, conventions, heading, resampling; numpy/scipy only);
``cli`` is the command line and the bag writing. Format and sign rules: docs/motion_records.md.
"""
