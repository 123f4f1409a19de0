// Explicit double instantiations of the HROM core templates are added here.
