"""The specification both the producer and the checker trust: scheme files and the weight grammar
(:mod:`.scheme`, :mod:`.expr`), exact arithmetic in Q(zeta_M) (:mod:`.numtheory`, :mod:`.field`,
:mod:`.poly`, :mod:`.linalg`), sector topology and stencils (:mod:`.topology`), the Fourier blocks
(:mod:`.blocks`), the control nets of the characteristic map (:mod:`.nets`) and the canonical
form of a certificate (:mod:`.canonical`)."""
