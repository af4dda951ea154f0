"""The textbook wheelset as a contact table (Wickens, Fundamentals of Rail Vehicle
Dynamics, 2003): the tests that check the vehicle models against closed forms and
independent textbook models share it."""
import numpy as np

from ttb_env.contact import ContactTable, Materials

R0, B = 0.46, 0.75             # rolling radius, half the contact-point distance (m)
A_COEF, C11 = 1.4e-4, 4.0      # ellipse semi-axis per N^(1/3) (circular), Kalker C11 = C22


def textbook_table(lam: float, eps: float, y_max=0.01, dy=2e-5) -> ContactTable:
    """The textbook wheelset as a contact table: ``r = r0 +- lam y``, contact angle
    ``+-eps y`` (climbing positive on both sides), contact points at ``+-b`` from the
    wheelset centre, a circular Hertz patch, Kalker ``C11 = C22``, no spin coefficient."""
    y = np.arange(-y_max, y_max + 0.5 * dy, dy)
    n = y.size
    shp = (n, 2, 2)
    f = {k: np.full(shp, np.nan) for k in ("delta", "r", "Yc", "A", "B", "C_H", "a_coef",
                                           "b_coef", "C11", "C22", "C23")}
    gap = np.full(shp, np.inf)
    gap[:, :, 0] = 0.0
    f["delta"][:, 0, 0], f["delta"][:, 1, 0] = eps * y, -eps * y
    f["r"][:, 0, 0], f["r"][:, 1, 0] = R0 + lam * y, R0 - lam * y
    f["Yc"][:, 0, 0], f["Yc"][:, 1, 0] = y + B, y - B
    for k, v in (("A", 1.0), ("B", 1.0), ("C_H", 1.0e11), ("a_coef", A_COEF),
                 ("b_coef", A_COEF), ("C11", C11), ("C22", C11), ("C23", 0.0)):
        f[k][:, :, 0] = v
    return ContactTable(y=y, z0=np.zeros(n), phi0=np.zeros(n), gap=gap, r0=R0,
                        materials=Materials(), name="textbook", **f)


