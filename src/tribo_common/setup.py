from setuptools import find_packages, setup

package_name = 'tribo_common'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test', 'tests']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='tribosim developers',
    maintainer_email='tribosim@example.org',
    description='What every tribosim node package shares: units, validation messages, the bearing exchange types, the excitation model, time stamps, spinning a node, parameter files, the numba cache policy.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [],
    },
)
