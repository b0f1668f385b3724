//! Golden images of every example scene and plot, through the library API. OWNER: issue 5.
