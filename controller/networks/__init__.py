"""The networks (thesis ch. 3-4, eqs 58-71): sigmoidal networks initialised algebraically so
that their gradients equal the LQR gains and Riccati matrices at every design point.

The mirrored sigmoidal network with its Jacobians and weight gradients (``sigmoid``), the
algebraic training (``algebraic``) and the assembled PINN controller and critic (``pinn``).
Built on ``controller.design``.
"""
